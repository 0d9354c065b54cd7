#include "sources/cache.cpp"
