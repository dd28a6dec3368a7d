/* QEMU mps2-an386: 4 MiB of code memory at 0, 4 MiB of SRAM at 0x2000_0000.
 *
 * KEPT, the first 16 KiB of SRAM, is the `pil` firmware's kept flash (`src/kept.rs`): no
 * output section is placed there, so neither cortex-m-rt's start-up (which zeroes .bss and
 * copies .data) nor QEMU's ELF loader (which writes every loadable segment again on a
 * system reset, zero-filling .bss and .uninit) touches it, and its bytes survive
 * `SCB::sys_reset`. RAM (.data, .bss, .uninit, the stack at its top, 0x2040_0000) is the
 * rest. `src/kept.rs` holds the same origin and length as constants. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  KEPT  : ORIGIN = 0x20000000, LENGTH = 16K
  RAM   : ORIGIN = 0x20004000, LENGTH = 4M - 16K
}
