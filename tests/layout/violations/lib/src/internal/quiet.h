inline void Say() { std::puts("hello"); }
