#include "guidefield/sources/cache.h"
