#include "field/quality_kernel.h"
