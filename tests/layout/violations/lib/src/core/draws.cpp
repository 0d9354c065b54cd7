#include "guidefield/viz/heatmap.h"
#include <iostream>
void Report() { std::cerr << "done\n"; throw InputError("missing --scene"); }
