// The avx512 instance of the batch contact kernel (hooke_batch_body.inc); compiled with its own -m
// flags in BUILD and called only where the CPU runs them (hooke_batch.cc).
#define GRANULAR_BATCH_LANES 8
#define GRANULAR_BATCH_FUNCTION HookeBatchAvx512
#include "granular/contact/hooke_batch_body.inc"
