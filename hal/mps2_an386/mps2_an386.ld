/* Memory layout of the slimo image on the mps2-an386 (AN386 memory map): code and constants
 * in ZBT SSRAM1 (QEMU loads the ELF there, as the board's boot ROM copies a flash image),
 * data, bss and the stack in ZBT SSRAM2/3. The sizes below are the budget the size report
 * checks against a real drive's part (a 256 KiB flash / 64 KiB RAM Cortex-M4F), not the
 * FPGA board's 4 MiB. */
ENTRY(reset_handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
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
