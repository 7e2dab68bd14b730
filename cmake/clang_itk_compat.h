// Clang builds only (the asan preset): Debian's ITK 5.2 describes GCC alone
// in itk_compiler_detection.h and stops with "Unsupported compiler" under
// clang. Its detection is run here once with __clang__ hidden, so that it
// takes the GCC path (clang reports GCC 7.5 there, -fgnuc-version: new
// enough for ITK, old enough that glibc uses no attribute clang lacks);
// its include guard keeps ITK's own includes from running it again.
#pragma once
#pragma push_macro("__clang__")
#undef __clang__
#include <itk_compiler_detection.h>
#pragma pop_macro("__clang__")
