/*
 * fuzz_vn.c — libFuzzer target: raw bytes into the VectorNav stream parser.
 * The first input byte sets the chunk size of the pushes; the rest is the
 * stream, checked by check_stream (fuzz_vn_checks.h).
 */
#include "fuzz_vn_checks.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    check_stream(data + 1, size - 1, 1 + data[0] % 64);
    return 0;
}
