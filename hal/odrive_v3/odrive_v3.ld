/* Memory layout of the slimo images on the STM32F405RG (RM0090 2.3, DS8626 memory map): code
 * and constants in flash from 0x0800_0000 (aliased at 0 when booting from flash, where the
 * vector table is read), data, bss and the stack in SRAM1 and SRAM2 (contiguous, 128 KiB).
 * The flash budget leaves the last 128 KiB sector (sector 11, 0x080E_0000) to the parameter
 * set. */
ENTRY(reset_handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 896K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

STACK_SIZE = 4K;

SECTIONS
{
  /* The initial stack pointer, then the vectors from reset on (hal/cortex_m/vector_table.hpp). */
  .vectors : { LONG(linker_stack_top) KEEP(*(.vectors)) } > FLASH

  .text : {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  /* Static constructors of the C++ objects (run by the startup code before main). */
  .init_array : {
    linker_init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    linker_init_array_end = .;
  } > FLASH

  /* Exception-unwinding tables: the build checks that this stays empty (-fno-exceptions). */
  .ARM.exidx : { linker_exidx_start = .; *(.ARM.exidx*) linker_exidx_end = .; } > FLASH

  .data : {
    linker_data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    linker_data_end = .;
  } > RAM AT > FLASH
  linker_data_load = LOADADDR(.data);

  .bss (NOLOAD) : {
    linker_bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    linker_bss_end = .;
  } > RAM

  /* Kept across a reset: the fault record the fault handlers leave for the next boot. */
  .noinit (NOLOAD) : { *(.noinit .noinit.*) . = ALIGN(4); } > RAM

  .stack (NOLOAD) : {
    . = ALIGN(8);
    linker_stack_bottom = .;
    . += STACK_SIZE;
    linker_stack_top = .;
  } > RAM

}
