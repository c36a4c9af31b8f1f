/* Test-only: the dense formulation of src/dense.c instantiated in quadruple
 * precision (__float128, libquadmath), the judge of the accuracy tests.  Both
 * the order-n code (double) and the library's long-double dense code are
 * compared with it: for a 100-link spatial beam cond(M) reaches 1e12, so only
 * a judge with more digits than either can tell who is right. */
#ifndef BD_JUDGE_QUAD_H
#define BD_JUDGE_QUAD_H
#include <quadmath.h>
__extension__ typedef __float128 bd_quad;
#define DREAL bd_quad
#define DNAME(x) bd_denseq_##x
#define DTYPE bd_denseq
#define DSQRT sqrtq
#define DSIN sinq
#define DCOS cosq
typedef struct bd_denseq bd_denseq;
#include "../src/dense.c"
#undef DREAL
#undef DNAME
#undef DTYPE
#undef DSQRT
#undef DSIN
#undef DCOS
#endif
