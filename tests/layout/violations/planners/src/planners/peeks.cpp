#include "guidefield/field/field.h"
#include "guidefield/store/field_store.h"
void Fail() { throw InputError("walks: use '--walks 3'"); }
