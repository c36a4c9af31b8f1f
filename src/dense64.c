/* The dense reference formulation in plain double: the "conventional code"
 * baseline of the right-hand-side benchmark (same source as dense.c). */
#define DREAL double
#define DNAME(x) bd_dense64_##x
#define DTYPE bd_dense64
#define DSQRT sqrt
#define DSIN sin
#define DCOS cos
#include "dense.c"
