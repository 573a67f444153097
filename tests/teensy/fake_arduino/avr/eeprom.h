#pragma once
/// Host fake of the Teensyduino <avr/eeprom.h>: the 2 KB EEPROM emulation of the MK20DX256
/// as fake::board().eeprom (erased = 0xFF), addressed like the core by pointer-sized offsets.

#include <cstdint>

#define E2END 0x7FF

void eeprom_read_block(void* buf, const void* addr, std::uint32_t len);
void eeprom_write_block(const void* buf, void* addr, std::uint32_t len);
