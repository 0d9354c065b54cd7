#include "scene/io/mesh_scan.h"
