// The few C++ runtime entry points a no-heap, no-exception image can still
// reference. Defining them here keeps libstdc++'s versions (which pull in
// std::terminate, the unwinder and malloc) out of the link.
#include <cstddef>

extern "C" void __cxa_pure_virtual() {
  for (;;) __asm volatile("nop");  // a pure virtual call is a bug: hang, the IWDG resets
}

// Virtual destructors make the compiler emit deleting destructors that name
// operator delete, although nothing is ever allocated: make such a call trap.
void operator delete(void*) noexcept { __cxa_pure_virtual(); }
void operator delete(void*, std::size_t) noexcept { __cxa_pure_virtual(); }
