#!/usr/bin/env python3
"""The Teensy image checker (firmware/teensy/cmake/check_image.py) fails on what it must catch:
objects that reference the heap, sections over the flash or RAM budget; passes on a clean,
small object; and never leaves a .hex behind after a failure. Objects are compiled here with
arm-none-eabi-g++ for the Teensy's CPU."""
import argparse
import os
import subprocess
import sys

SOURCES = {
    "clean.cpp": "int twice(int x) { return 2 * x; }\nint g_table[16];\n",
    "uses_malloc.cpp": "#include <cstdlib>\nvoid* grab() { return std::malloc(16); }\n",
    "uses_free.cpp": "#include <cstdlib>\nvoid drop(void* p) { std::free(p); }\n",
    "uses_new.cpp": "int* make() { return new int(3); }\n",
    "uses_array_delete.cpp": "void kill(int* p) { delete[] p; }\n",
    "uses_sbrk.cpp": "extern \"C\" void* _sbrk(int);\nvoid* grow() { return _sbrk(64); }\n",
    "big_ram.cpp": "unsigned char g_big[20000];\nunsigned char* big() { return g_big; }\n",
    "big_flash.cpp": "extern const unsigned char g_rom[70000] = {1};\n",
}


def main():
    p = argparse.ArgumentParser()
    for opt in ("checker", "gxx", "nm", "objdump", "objcopy", "workdir"):
        p.add_argument("--" + opt, required=True)
    a = p.parse_args()
    os.makedirs(a.workdir, exist_ok=True)
    objs = {}
    for name, text in SOURCES.items():
        src = os.path.join(a.workdir, name)
        with open(src, "w") as f:
            f.write(text)
        obj = src[:-4] + ".o"
        subprocess.run([a.gxx, "-mcpu=cortex-m4", "-mthumb", "-O2", "-fno-exceptions",
                        "-fno-rtti", "-c", src, "-o", obj], check=True)
        objs[name[:-4]] = obj

    failures = []

    def check(label, args, expect_ok, expect_text=None):
        r = subprocess.run([sys.executable, a.checker, "--name", "t"] + args,
                           capture_output=True, text=True)
        out = r.stdout + r.stderr
        ok = r.returncode == 0
        status = "ok" if ok == expect_ok and (expect_text is None or expect_text in out) else "WRONG"
        print("%-34s exit %d  %s" % (label, r.returncode, status))
        if status != "ok":
            failures.append(label)
            print(out)

    heap = ["--nm", a.nm, "--objects"]
    check("clean object", heap + [objs["clean"]], True)
    check("malloc", heap + [objs["clean"], objs["uses_malloc"]], False, "malloc")
    check("free", heap + [objs["uses_free"]], False, "free")
    check("operator new", heap + [objs["uses_new"]], False, "_Znwj")
    check("operator delete[]", heap + [objs["uses_array_delete"]], False, "_ZdaPv")
    check("_sbrk", heap + [objs["uses_sbrk"]], False, "_sbrk")

    def budget(obj):
        return ["--objdump", a.objdump, "--elf", obj, "--flash-max", "65536", "--ram-max", "16384"]

    check("within budget", budget(objs["clean"]), True, "flash")
    check("RAM over budget", budget(objs["big_ram"]), False, "RAM")
    check("flash over budget", budget(objs["big_flash"]), False, "flash")

    hexfile = os.path.join(a.workdir, "stale.hex")
    with open(hexfile, "w") as f:
        f.write("stale\n")
    check("failure removes the old hex", budget(objs["big_ram"]) + ["--objcopy", a.objcopy,
                                                                    "--hex", hexfile], False)
    if os.path.exists(hexfile):
        failures.append("hex left behind")
        print("a .hex is left behind after a failed check")
    check("success writes the hex", budget(objs["clean"]) + ["--objcopy", a.objcopy,
                                                             "--hex", hexfile], True)
    if not os.path.exists(hexfile):
        failures.append("no hex written")
        print("no .hex after a passed check")

    if failures:
        print("FAILED: " + ", ".join(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
