// Shapes with known symmetries, generated in code, for testing symmetry detection: the
// analytic primitives, the arms bodies and the catalogue of built-in shapes by name.
#pragma once

#include "kernels/arms_body.h"
#include "kernels/builtin_shapes.h"
#include "kernels/primitive_shapes.h"
