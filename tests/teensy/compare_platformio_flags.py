#!/usr/bin/env python3
"""platformio.ini (the user's build of the Teensy 3.2 image) and the CMake preset teensy31 must
compile our sources the same way: the build_flags of [env:teensy31] must be exactly the project
flags CMake exports (firmware/teensy/cmake/teensy31_flags.cmake -> teensy31_flags.txt), and the
board and f_cpu must imply the MCU and F_CPU defines the CMake build passes.

--self-test: the comparison must report a difference for each of a few one-line changes on
either side (and none for the files as they are).
"""
import argparse
import configparser
import os
import sys

ENV = "env:teensy31"
BOARD_MCU = {"teensy31": "__MK20DX256__", "teensy30": "__MK20DX128__"}


def pio_flags(ini_text, root, eigen):
    """(build_flags as normalised lines, board, f_cpu, build_unflags) of [env:teensy31]."""
    cp = configparser.ConfigParser(interpolation=None, comment_prefixes=(";", "#"),
                                   inline_comment_prefixes=(";",))
    cp.read_string(ini_text)
    env = cp[ENV]
    project_dir = os.path.join(root, "firmware", "teensy")
    flags = []
    for line in env.get("build_flags", "").splitlines():
        line = line.strip()
        if not line:
            continue
        line = line.replace("${PROJECT_DIR}", project_dir)
        line = line.replace("${sysenv.EIGEN3_INCLUDE_DIR}", eigen)
        if line.startswith("-D "):
            line = "-D" + line[3:].strip()
        if line.startswith("-I"):
            line = "-I" + os.path.normpath(line[2:].strip())
        elif line.startswith("-isystem"):
            line = "-isystem " + os.path.normpath(line[len("-isystem"):].strip())
        flags.append(line)
    unflags = env.get("build_unflags", "").split()
    return flags, env.get("board", ""), env.get("board_build.f_cpu", ""), unflags


def cmake_flags(flags_text):
    """(project flags, board defines, flags PlatformIO must remove) of the exported file."""
    project, board, unflags = [], [], []
    for line in flags_text.splitlines():
        line = line.strip()
        if not line:
            continue
        if line.startswith("board "):
            board.append(line[len("board "):])
        elif line.startswith("unflag "):
            unflags.append(line[len("unflag "):])
        elif line.startswith("-I"):
            project.append("-I" + os.path.normpath(line[2:]))
        elif line.startswith("-isystem "):
            project.append("-isystem " + os.path.normpath(line[len("-isystem "):]))
        else:
            project.append(line)
    return project, board, unflags


def compare(ini_text, flags_text, root, eigen):
    """Differences as human-readable lines (empty = equivalent)."""
    problems = []
    pio, board, f_cpu, pio_unflags = pio_flags(ini_text, root, eigen)
    cm, board_defines, must_unflag = cmake_flags(flags_text)
    for f in must_unflag:
        if f not in pio_unflags:
            problems.append("PlatformIO's Teensy platform adds %s, which the CMake build does not "
                            "use: platformio.ini build_unflags must remove it" % f)
    for dup in sorted({f for f in pio if pio.count(f) > 1}):
        problems.append("platformio.ini build_flags repeats %s" % dup)
    for f in sorted(set(cm) - set(pio)):
        problems.append("CMake uses %s, platformio.ini build_flags does not" % f)
    for f in sorted(set(pio) - set(cm)):
        problems.append("platformio.ini build_flags has %s, the CMake build does not" % f)
    mcu = BOARD_MCU.get(board)
    if mcu is None:
        problems.append("platformio.ini board %r is not a Teensy 3.x board this check knows" % board)
    elif "-D" + mcu not in board_defines:
        problems.append("platformio.ini board %s implies -D%s, CMake defines %s"
                        % (board, mcu, " ".join(d for d in board_defines if d.startswith("-D__"))))
    want_fcpu = "-DF_CPU=" + f_cpu.rstrip("Ll").strip()
    if want_fcpu not in board_defines:
        problems.append("platformio.ini board_build.f_cpu = %s, CMake defines %s"
                        % (f_cpu, " ".join(d for d in board_defines if d.startswith("-DF_CPU"))))
    return problems


def replace_once(text, old, new):
    if old not in text:
        raise SystemExit("self-test: %r not found, the mutation would test nothing" % old)
    return text.replace(old, new, 1)


def self_test(ini_text, flags_text, root, eigen):
    ok = True
    if compare(ini_text, flags_text, root, eigen):
        print("self-test: the unmodified files differ already", file=sys.stderr)
        ok = False
    mutations = [
        ("platformio.ini without -O2", replace_once(ini_text, "    -O2\n", ""), flags_text),
        ("platformio.ini with -O3", replace_once(ini_text, "    -O2\n", "    -O3\n"), flags_text),
        ("platformio.ini with an extra define",
         replace_once(ini_text, "    -DUSB_SERIAL\n", "    -DUSB_SERIAL\n    -DRWP_EXTRA=1\n"),
         flags_text),
        ("platformio.ini at 48 MHz",
         replace_once(ini_text, "board_build.f_cpu = 72000000L", "board_build.f_cpu = 48000000L"),
         flags_text),
        ("platformio.ini keeps -fsingle-precision-constant",
         replace_once(ini_text, " -fsingle-precision-constant\n", "\n"), flags_text),
        ("CMake without -fno-rtti", ini_text, replace_once(flags_text, "-fno-rtti\n", "")),
        ("CMake with float -> double", ini_text,
         replace_once(flags_text, "-DRWP_REAL_TYPE=float", "-DRWP_REAL_TYPE=double")),
        ("CMake for another MCU", ini_text,
         replace_once(flags_text, "board -D__MK20DX256__", "board -D__MK64FX512__")),
    ]
    for name, ini, flags in mutations:
        found = compare(ini, flags, root, eigen)
        print("self-test: %s -> %s" % (name, "; ".join(found) if found else "NOT DETECTED"))
        ok = ok and bool(found)
    return ok


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ini", required=True)
    p.add_argument("--flags", required=True)
    p.add_argument("--root", required=True, help="repository root")
    p.add_argument("--eigen", required=True, help="Eigen include directory")
    p.add_argument("--self-test", action="store_true")
    a = p.parse_args()
    with open(a.ini) as f:
        ini_text = f.read()
    with open(a.flags) as f:
        flags_text = f.read()
    root, eigen = os.path.normpath(a.root), os.path.normpath(a.eigen)
    if a.self_test:
        return 0 if self_test(ini_text, flags_text, root, eigen) else 1
    problems = compare(ini_text, flags_text, root, eigen)
    for line in problems:
        print(line, file=sys.stderr)
    if problems:
        print("platformio.ini and the CMake teensy31 build differ (fix one side: "
              "firmware/teensy/platformio.ini or firmware/teensy/cmake/teensy31_flags.cmake)",
              file=sys.stderr)
        return 1
    pio, _, _, _ = pio_flags(ini_text, root, eigen)
    print("platformio.ini build_flags == CMake teensy31 flags (%d flags)" % len(pio))
    return 0


if __name__ == "__main__":
    sys.exit(main())
