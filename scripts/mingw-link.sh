#!/bin/sh
# Linker for x86_64-pc-windows-gnu (.cargo/config.toml): MinGW gcc, with fmi-sys's callback_log
# removed from the .def export list that rustc writes for a cdylib (passed as -Wl,<dir>/list.def).
# Everything else is passed on unchanged.
for a in "$@"; do
    case "$a" in
        *.def)
            f="${a#-Wl,}"
            if [ -f "$f" ]; then sed -i '/^[[:space:]]*"\{0,1\}callback_log"\{0,1\}[[:space:]]*$/d' "$f"; fi ;;
    esac
done
exec "${CRANE_FMU_MINGW_GCC:-x86_64-w64-mingw32-gcc}" "$@"
