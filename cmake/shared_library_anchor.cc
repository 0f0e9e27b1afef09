// Nothing: libhoverguard.so is the whole archives of the static targets (HoverguardInstall.cmake).
