// embedded/startup.cpp: reset handler and vector table for the Cortex-M4F target. Copies .data,
// zeroes .bss, paints the stack, enables the FPU, runs static constructors and app_main, then exits
// through semihosting with app_main's verdict.
#include <cstdint>

#include "semihosting.hpp"

extern "C" {
extern std::uint32_t _data_load, _data_start, _data_end, _bss_start, _bss_end;
extern std::uint32_t _stack_bottom, _stack_top;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int app_main();
void reset_handler();
void fault_handler();
}

constexpr std::uint32_t kStackPaint = 0xDEADBEEFu;

extern "C" void reset_handler() {
  // FPU: full access for CP10 and CP11 (CPACR), before any float instruction.
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u) |= (0xFu << 20);
  asm volatile("dsb\n\tisb" ::: "memory");
  for (std::uint32_t *src = &_data_load, *dst = &_data_start; dst < &_data_end;) *dst++ = *src++;
  for (std::uint32_t* p = &_bss_start; p < &_bss_end;) *p++ = 0;
  // Paint the stack below the current frame, leaving 256 bytes for this function.
  std::uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = &_stack_bottom; p < sp - 64; ++p) *p = kStackPaint;
  for (auto** f = __init_array_start; f < __init_array_end; ++f) (**f)();
  dremlib::embedded::exit(app_main() == 0);
}

/// Bytes of stack that were ever written since reset (the painted words that changed).
extern "C" std::uint32_t drem_stack_high_water() {
  const std::uint32_t* p = &_stack_bottom;
  while (p < &_stack_top && *p == kStackPaint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&_stack_top) -
                                    reinterpret_cast<std::uintptr_t>(p));
}

extern "C" void fault_handler() {
  dremlib::embedded::write("drem: hard fault\n");
  dremlib::embedded::exit(false);
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])() = {
    reinterpret_cast<void (*)()>(&_stack_top),
    reset_handler,
    fault_handler,  // NMI
    fault_handler,  // HardFault
    fault_handler,  // MemManage
    fault_handler,  // BusFault
    fault_handler,  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    fault_handler,  // SVC
    fault_handler,  // DebugMon
    nullptr,
    fault_handler,  // PendSV
    fault_handler,  // SysTick
};
