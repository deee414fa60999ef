# lt3b plots of case 10N, run in this directory as gnuplot plots.gp. Each image is written as NAME.tmp, which lt3b renames
# once gnuplot has succeeded.
set encoding utf8

reset
set terminal pngcairo enhanced font 'Sans,12' size 1200,700
set output 'trajectory_xy.png.tmp'
set title 'lt3b case 10N' noenhanced
set grid
set key below box
set size ratio -1
set xlabel 'x_E [LU]'
set ylabel 'y [LU]'
set label 'L1' at 0.849065726,0 offset 0.6,0.8 front
set label 'target' at 0.835535764,0 offset 0.6,-0.8 front
plot 'plots.dat' index 0 using 2:3 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 2:3 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced, '+' using (0):(0):(0.0165922322) every ::0::0 with circles fs solid 0.8 lc rgb '#2a6fbf' title 'Earth (true size)', '+' using (1):(0):(0.00451971228) every ::0::0 with circles fs solid 0.8 lc rgb '#777777' title 'Moon (true size)', '+' using (1):(0) every ::0::0 with points pt 6 ps 1.5 lc rgb '#777777' notitle, '+' using (0.849065726):(0) every ::0::0 with points pt 2 ps 2 lw 2 lc rgb 'black' title 'L1', '+' using (0.835535764):(0) every ::0::0 with points pt 7 ps 1.5 lc rgb 'red' title 'target'
unset output

reset
set terminal svg enhanced font 'Sans,12' background '#ffffff' size 1200,700
set output 'trajectory_xy.svg.tmp'
set title 'lt3b case 10N' noenhanced
set grid
set key below box
set size ratio -1
set xlabel 'x_E [LU]'
set ylabel 'y [LU]'
set label 'L1' at 0.849065726,0 offset 0.6,0.8 front
set label 'target' at 0.835535764,0 offset 0.6,-0.8 front
plot 'plots.dat' index 0 using 2:3 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 2:3 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced, '+' using (0):(0):(0.0165922322) every ::0::0 with circles fs solid 0.8 lc rgb '#2a6fbf' title 'Earth (true size)', '+' using (1):(0):(0.00451971228) every ::0::0 with circles fs solid 0.8 lc rgb '#777777' title 'Moon (true size)', '+' using (1):(0) every ::0::0 with points pt 6 ps 1.5 lc rgb '#777777' notitle, '+' using (0.849065726):(0) every ::0::0 with points pt 2 ps 2 lw 2 lc rgb 'black' title 'L1', '+' using (0.835535764):(0) every ::0::0 with points pt 7 ps 1.5 lc rgb 'red' title 'target'
unset output

reset
set terminal pngcairo enhanced font 'Sans,12' size 1100,850
set output 'trajectory_3d.png.tmp'
set title 'lt3b case 10N' noenhanced
set grid
set key top left box opaque
set view 60,30
set xyplane at 0
set xlabel 'x_E [LU]'
set ylabel 'y [LU]'
set zlabel 'z [LU]' rotate parallel
splot 'plots.dat' index 0 using 2:3:4 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 2:3:4 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced, '+' using (0):(0):(0) every ::0::0 with points pt 7 ps 2.5 lc rgb '#2a6fbf' title 'Earth', '+' using (1):(0):(0) every ::0::0 with points pt 7 ps 1.5 lc rgb '#777777' title 'Moon', '+' using (0.849065726):(0):(0) every ::0::0 with points pt 2 ps 2 lw 2 lc rgb 'black' title 'L1', '+' using (0.835535764):(0):(-0.0222775563) every ::0::0 with points pt 7 ps 1.5 lc rgb 'red' title 'target'
unset output

reset
set terminal svg enhanced font 'Sans,12' background '#ffffff' size 1100,850
set output 'trajectory_3d.svg.tmp'
set title 'lt3b case 10N' noenhanced
set grid
set key top left box opaque
set view 60,30
set xyplane at 0
set xlabel 'x_E [LU]'
set ylabel 'y [LU]'
set zlabel 'z [LU]' rotate parallel
splot 'plots.dat' index 0 using 2:3:4 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 2:3:4 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced, '+' using (0):(0):(0) every ::0::0 with points pt 7 ps 2.5 lc rgb '#2a6fbf' title 'Earth', '+' using (1):(0):(0) every ::0::0 with points pt 7 ps 1.5 lc rgb '#777777' title 'Moon', '+' using (0.849065726):(0):(0) every ::0::0 with points pt 2 ps 2 lw 2 lc rgb 'black' title 'L1', '+' using (0.835535764):(0):(-0.0222775563) every ::0::0 with points pt 7 ps 1.5 lc rgb 'red' title 'target'
unset output

reset
set terminal pngcairo enhanced font 'Sans,12' size 1100,950
set output 'thrust.png.tmp'
set multiplot layout 3,1 margins 0.09,0.97,0.15,0.93 spacing 0,0.08 title 'lt3b case 10N' noenhanced
set grid
set xlabel 'time [TU]   (1 TU = 4.3481 days)'
unset key
set ylabel 'a_r [mm/s^2]'
plot 'plots.dat' index 0 using 1:5 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:5 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced
set ylabel 'a_{θ} [mm/s^2]'
plot 'plots.dat' index 0 using 1:6 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:6 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced
set key at screen 0.5,0.01 center bottom box
set ylabel 'a_z [mm/s^2]'
plot 'plots.dat' index 0 using 1:7 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:7 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced
unset multiplot
unset output

reset
set terminal svg enhanced font 'Sans,12' background '#ffffff' size 1100,950
set output 'thrust.svg.tmp'
set multiplot layout 3,1 margins 0.09,0.97,0.15,0.93 spacing 0,0.08 title 'lt3b case 10N' noenhanced
set grid
set xlabel 'time [TU]   (1 TU = 4.3481 days)'
unset key
set ylabel 'a_r [mm/s^2]'
plot 'plots.dat' index 0 using 1:5 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:5 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced
set ylabel 'a_{θ} [mm/s^2]'
plot 'plots.dat' index 0 using 1:6 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:6 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced
set key at screen 0.5,0.01 center bottom box
set ylabel 'a_z [mm/s^2]'
plot 'plots.dat' index 0 using 1:7 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:7 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced
unset multiplot
unset output

reset
set terminal pngcairo enhanced font 'Sans,12' size 1100,600
set output 'mass.png.tmp'
set title 'lt3b case 10N' noenhanced
set grid
set xlabel 'time [TU]   (1 TU = 4.3481 days)'
set key top right box opaque
set ylabel 'mass fraction m'
plot 'plots.dat' index 0 using 1:8 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:8 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced
unset output

reset
set terminal svg enhanced font 'Sans,12' background '#ffffff' size 1100,600
set output 'mass.svg.tmp'
set title 'lt3b case 10N' noenhanced
set grid
set xlabel 'time [TU]   (1 TU = 4.3481 days)'
set key top right box opaque
set ylabel 'mass fraction m'
plot 'plots.dat' index 0 using 1:8 with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:8 with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced
unset output

reset
set terminal pngcairo enhanced font 'Sans,12' size 1100,600
set output 'altitude.png.tmp'
set title 'lt3b case 10N' noenhanced
set grid
set xlabel 'time [TU]   (1 TU = 4.3481 days)'
set key top left box opaque
set logscale y
set ylabel 'altitude over the Earth [km]'
plot 'plots.dat' index 0 using 1:($9 >= 1 ? $9 : 1/0) with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:($9 >= 1 ? $9 : 1/0) with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced, 200 with lines dt 2 lw 2 lc rgb 'black' title 'bound, 200 km'
unset output

reset
set terminal svg enhanced font 'Sans,12' background '#ffffff' size 1100,600
set output 'altitude.svg.tmp'
set title 'lt3b case 10N' noenhanced
set grid
set xlabel 'time [TU]   (1 TU = 4.3481 days)'
set key top left box opaque
set logscale y
set ylabel 'altitude over the Earth [km]'
plot 'plots.dat' index 0 using 1:($9 >= 1 ? $9 : 1/0) with lines lt 1 lw 1.5 title 'CR3BP' noenhanced, 'plots.dat' index 1 using 1:($9 >= 1 ? $9 : 1/0) with lines lt 2 lw 1.5 title 'ephemeris (real Earth-Moon frame, pulsating)' noenhanced, 200 with lines dt 2 lw 2 lc rgb 'black' title 'bound, 200 km'
unset output
