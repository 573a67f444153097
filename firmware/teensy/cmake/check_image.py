#!/usr/bin/env python3
"""Checks of the Teensy 3.2 image, run by the build on every build of rwp-fw-teensy31.

--nm NM --objects OBJ...   our own objects reference no heap (malloc/free/new/delete/_sbrk)
--objdump OD --elf ELF     flash = text + data <= --flash-max, RAM = data + bss <= --ram-max
--objcopy OC --hex HEX     write the Intel hex image, only when every check passed

Exit status 0 when everything passed; 1 (with the reason on stderr) otherwise. Any old HEX is
removed first, so a failed check never leaves a flashable image behind.
"""
import argparse
import os
import re
import subprocess
import sys

# The C heap (and the newlib reentrant variants) and the break it grows with.
HEAP_FUNCTIONS = {
    "malloc", "free", "calloc", "realloc", "reallocarray", "memalign", "aligned_alloc",
    "posix_memalign", "valloc", "pvalloc", "strdup", "strndup", "sbrk",
}
HEAP_SYMBOL = re.compile(
    r"^(?:_?(?:%s)|_(?:%s)_r|_sbrk(?:_r)?|_Zn[wa]\w*|_Zd[la]\w*)$"
    % ("|".join(sorted(HEAP_FUNCTIONS)), "|".join(sorted(HEAP_FUNCTIONS))))


def heap_references(nm, objects):
    """[(object, symbol)] of undefined heap symbols in the objects."""
    found = []
    for obj in objects:
        out = subprocess.run([nm, "-u", obj], check=True, capture_output=True, text=True).stdout
        for line in out.splitlines():
            fields = line.split()
            if fields and HEAP_SYMBOL.match(fields[-1]):
                found.append((obj, fields[-1]))
    return found


def section_sizes(objdump, elf):
    """(text, data, bss) of the image [bytes], from the section flags: text = loaded read-only,
    data = loaded writable (in flash as its initial image, and in RAM), bss = allocated, not
    loaded (zeroed or NOLOAD RAM). Not arm-none-eabi-size's Berkeley figures: the Teensy core's
    .data holds .fastrun code, so size counts all of .data as text and under-reports RAM."""
    out = subprocess.run([objdump, "-h", elf], check=True, capture_output=True, text=True).stdout
    lines = out.splitlines()
    text = data = bss = 0
    for i, line in enumerate(lines[:-1]):
        fields = line.split()
        if len(fields) < 7 or not fields[0].isdigit():
            continue
        size = int(fields[2], 16)
        flags = {f.strip() for f in lines[i + 1].split(",")}
        if "ALLOC" not in flags:
            continue
        if "LOAD" not in flags:
            bss += size
        elif "READONLY" in flags:
            text += size
        else:
            data += size
    return text, data, bss


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--name", default="image")
    p.add_argument("--nm")
    p.add_argument("--objects", nargs="*", default=[])
    p.add_argument("--objdump")
    p.add_argument("--elf")
    p.add_argument("--flash-max", type=int)
    p.add_argument("--ram-max", type=int)
    p.add_argument("--objcopy")
    p.add_argument("--hex")
    a = p.parse_args()

    if a.hex and os.path.exists(a.hex):
        os.remove(a.hex)
    ok = True
    if a.nm:
        if not a.objects:
            p.error("--nm needs --objects")
        refs = heap_references(a.nm, a.objects)
        for obj, sym in refs:
            print("%s: heap reference %s in %s" % (a.name, sym, obj), file=sys.stderr)
        if refs:
            print("%s: FAILED: our objects must not use the heap" % a.name, file=sys.stderr)
            ok = False
        else:
            print("%s: no heap references in %d own objects" % (a.name, len(a.objects)))
    if a.objdump:
        if not a.elf or a.flash_max is None or a.ram_max is None:
            p.error("--objdump needs --elf, --flash-max and --ram-max")
        text, data, bss = section_sizes(a.objdump, a.elf)
        flash, ram = text + data, data + bss
        print("%s: flash %d B / %d, RAM %d B / %d (text %d, data %d, bss %d)"
              % (a.name, flash, a.flash_max, ram, a.ram_max, text, data, bss))
        if flash > a.flash_max:
            print("%s: FAILED: flash %d B over the budget of %d B"
                  % (a.name, flash, a.flash_max), file=sys.stderr)
            ok = False
        if ram > a.ram_max:
            print("%s: FAILED: static RAM %d B over the budget of %d B"
                  % (a.name, ram, a.ram_max), file=sys.stderr)
            ok = False
    if ok and a.objcopy:
        if not a.elf or not a.hex:
            p.error("--objcopy needs --elf and --hex")
        subprocess.run([a.objcopy, "-O", "ihex", "-R", ".eeprom", a.elf, a.hex], check=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
