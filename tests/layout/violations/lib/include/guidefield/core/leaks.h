#include "internal/files.h"
#include <guidefield/internal/number.h>
