/* Cortex-M4F with the memory of QEMU's mps2-an386 (the PIL machine). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
