/* Test shim for Wine 8 (Debian bookworm), which has no bcryptprimitives.dll: Rust's standard
 * library (>= 1.78) imports ProcessPrng from it on Windows; Windows 10 and later ship it.
 * ProcessPrng fills the buffer from RtlGenRandom (advapi32's SystemFunction036).
 * Built by tests/python/test_wine.py into the test's Wine prefix (system32). Not shipped. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG n = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, n))
            return FALSE;
        data += n;
        length -= n;
    }
    return TRUE;
}
