/* Linker script for QEMU's mps2-an386 (Cortex-M4, AN386 FPGA image).
 *
 * QEMU memory map (hw/arm/mps2.c, AN385/AN386):
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1 (4 MB)   -> code, vector table at 0 (VTOR reset 0)
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2&3 (4 MB) -> data, bss, stack
 *   0x40004000                CMSDK APB UART0 (RX IRQ 0, TX IRQ 1), 25 MHz APB clock
 *
 * The regions are deliberately limited to the Teensy 3.2's MK20DX256 (256 KB flash,
 * 64 KB RAM) so that an image which would not fit the real board does not link here either.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

/* Main stack at the top of RAM; its size is checked below so bss can never grow into it. */
__stack_size = 8K;
__stack_top = ORIGIN(RAM) + LENGTH(RAM);

ENTRY(Reset_Handler)

SECTIONS
{
    .text :
    {
        KEEP(*(.isr_vector))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
        __preinit_array_start = .;
        KEEP(*(.preinit_array))
        __preinit_array_end = .;
        __init_array_start = .;
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array))
        __init_array_end = .;
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    __data_load = LOADADDR(.data);
    .data :
    {
        . = ALIGN(4);
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        __bss_start = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM

    ASSERT(__bss_end + __stack_size <= __stack_top, "static RAM collides with the stack")

    /DISCARD/ : { *(.note.GNU-stack) }
}
