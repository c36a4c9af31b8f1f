/* Optimized serial N_Vector operations, bit for bit those of SUNDIALS 6.4.1
 * (internal; see nvfast.c). */
#ifndef BD_NVFAST_H
#define BD_NVFAST_H
#include <sundials/sundials_nvector.h>
/* Replace the hot operations of a serial vector (its clones inherit them);
 * call after N_VEnableFusedOps_Serial.  Returns 0, or -1 if v is not serial. */
int bd_nvector_fast_ops(N_Vector v);
#endif
