#!/bin/sh
# Builds the rig firmware (koopman_rig/koopman_rig.ino) for the Arduino MEGA 2560 with Debian's
# gcc-avr, avr-libc and arduino-core-avr, without the Arduino IDE: the Arduino core, the Wire
# library and the sketch compiled with avr-g++ -mmcu=atmega2560, linked, turned into .hex.
# Two variants: soft2d (one chamber, flex sensor) and soft3d (three chambers, IR camera).
#
#   packaging/firmware/build.sh [OUTPUT_DIR]      (default: <repo>/build-firmware)
#
# With KW_RIG_MODEL=FILE.h (a header from `koopman-cli export MODEL.json --c-header FILE.h`)
# a third image, koopman_rig-<soft2d|soft3d>-model.hex, predicts on board with that model
# (docs/hardware.md); KW_RIG_MODEL_CHAMBERS (default 1) picks the rig it is built for.
#
# Exit 0 with "skipped: gcc-avr not installed" when the toolchain is absent; non-zero on any
# compile or link error. Upload (not done here):
#   avrdude -p atmega2560 -c wiring -P /dev/ttyACM0 -b 115200 -D -U flash:w:koopman_rig-soft2d.hex:i
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-"$root/build-firmware"}
avr=${ARDUINO_AVR_DIR:-/usr/share/arduino/hardware/arduino/avr}

for tool in avr-gcc avr-g++ avr-objcopy avr-size; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "firmware: skipped: gcc-avr not installed ($tool missing; apt install gcc-avr avr-libc arduino-core-avr)"
        exit 0
    fi
done
if [ ! -f "$avr/cores/arduino/Arduino.h" ]; then
    echo "firmware: skipped: arduino-core-avr not installed ($avr/cores/arduino missing)"
    exit 0
fi

mcu="-mmcu=atmega2560 -DF_CPU=16000000L -DARDUINO=10819 -DARDUINO_AVR_MEGA2560 -DARDUINO_ARCH_AVR"
common="$mcu -Os -Wall -ffunction-sections -fdata-sections -flto"
includes="-I$avr/cores/arduino -I$avr/variants/mega -I$avr/libraries/Wire/src -I$root/core/freestanding"
cflags="$common -std=gnu11"
# WString.cpp of newer cores wants DECIMAL_DIG, which gcc-avr 5.4 gives C only: its builtin.
cxxflags="$common -std=gnu++11 -fno-exceptions -fno-threadsafe-statics -fpermissive -DDECIMAL_DIG=__DECIMAL_DIG__"

build_variant() {
    name=$1
    chambers=$2
    model=${3:-}
    dir="$out/$name"
    rm -rf "$dir"
    mkdir -p "$dir/core"
    objects=""
    for src in "$avr"/cores/arduino/*.c "$avr"/libraries/Wire/src/utility/twi.c; do
        obj="$dir/core/$(basename "$src").o"
        avr-gcc $cflags -w $includes -c "$src" -o "$obj"
        objects="$objects $obj"
    done
    for src in "$avr"/cores/arduino/*.cpp "$avr"/libraries/Wire/src/Wire.cpp; do
        obj="$dir/core/$(basename "$src").o"
        avr-g++ $cxxflags -w $includes -c "$src" -o "$obj"
        objects="$objects $obj"
    done
    for src in "$avr"/cores/arduino/*.S; do
        obj="$dir/core/$(basename "$src").o"
        avr-gcc $mcu -x assembler-with-cpp $includes -c "$src" -o "$obj"
        objects="$objects $obj"
    done
    # The sketch, as the IDE compiles it: Arduino.h first, then the .ino as C++. The sketch is
    # held to the warnings the project uses (-Wextra, -Werror) — the core is not ours.
    sketch="$dir/koopman_rig.cpp"
    { echo '#include <Arduino.h>'; echo '#line 1 "koopman_rig.ino"'; cat "$here/koopman_rig/koopman_rig.ino"; } > "$sketch"
    modelflags=""
    if [ -n "$model" ]; then
        # The sketch includes "rig_model.h" and calls rig_model_init/rig_model_step: the names
        # the generator derives from that file name.
        if ! grep -q 'rig_model_step' "$model"; then
            echo "firmware: $model does not declare rig_model_step: export it as rig_model.h (koopman-cli export MODEL.json --c-header rig_model.h)" >&2
            exit 1
        fi
        cp "$model" "$dir/rig_model.h"
        modelflags="-DKW_RIG_MODEL -I$dir"
    fi
    avr-g++ $cxxflags -Wextra -Werror -DKW_RIG_CHAMBERS="$chambers" $modelflags $includes -c "$sketch" -o "$dir/koopman_rig.o"
    avr-gcc $common -Wl,--gc-sections -o "$dir/koopman_rig-$name.elf" "$dir/koopman_rig.o" $objects -lm
    avr-objcopy -O ihex -R .eeprom "$dir/koopman_rig-$name.elf" "$out/koopman_rig-$name.hex"
    echo "firmware: $out/koopman_rig-$name.hex"
    avr-size -C --mcu=atmega2560 "$dir/koopman_rig-$name.elf" | grep -E 'Program|Data'
}

build_variant soft2d 1
build_variant soft3d 3
if [ -n "${KW_RIG_MODEL:-}" ]; then
    chambers=${KW_RIG_MODEL_CHAMBERS:-1}
    rig=soft2d
    [ "$chambers" = 1 ] || rig=soft3d
    build_variant "$rig-model" "$chambers" "$KW_RIG_MODEL"
fi
