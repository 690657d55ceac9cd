# aeolianDPMFoam: time series of the run log (postProcessing/cloud/*/cloudLog.dat)
# Copyright (C) 2026 aeolianDPMFoam developers
# License: GPL-3.0-or-later
#   gnuplot -e "log='cloudLog.dat'; out='cloudLog.png'" plotCloudLog.gp
set terminal pngcairo size 1000,700
set output out
set multiplot layout 3,1
set grid
set xlabel "t [s]"
set ylabel "airborne [kg/m2]"
plot log u 1:4 w l lw 2 t "airborne mass per bed area"
set ylabel "Q [kg/m/s]"
plot log u 1:6 w l lw 2 t "horizontal mass flux"
set ylabel "bed surface [mm]"
plot log u 1:($5*1e3) w l lw 2 t "bed surface height"
unset multiplot
