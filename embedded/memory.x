/* STM32F405RG, the MCU of QEMU's netduinoplus2 board: 1 MiB flash, 128 KiB SRAM (the 64 KiB
   core-coupled RAM is left unused, so the figures hold for any STM32F4 with 128 KiB). */
MEMORY
{
  FLASH : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
