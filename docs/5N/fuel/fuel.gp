set datafile separator ','
set terminal pngcairo size 1000,700
set output 'fuel_throttle.png.tmp'
set multiplot layout 2,1
set xlabel 't (TU)'
set ylabel 'u'
set yrange [-0.1:1.1]
plot 'fuel.csv' every ::1 using 1:9 with lines lc rgb 'red' title 'throttle'
set ylabel 'S'
set autoscale y
plot 'fuel.csv' every ::1 using 1:10 with lines lc rgb 'blue' title 'switching function', 0 with lines lc rgb 'black' notitle
unset multiplot
set output 'fuel_trajectory.png.tmp'
set size ratio -1
set xlabel 'x_E (LU)'
set ylabel 'y (LU)'
plot 'fuel.csv' every ::1 using ($2+0.012150582):($9 > 0.5 ? $3 : 1/0) with points pt 7 ps 0.3 lc rgb 'red' title 'burn', 'fuel.csv' every ::1 using ($2+0.012150582):($9 > 0.5 ? 1/0 : $3) with points pt 7 ps 0.3 lc rgb 'blue' title 'coast'
set size noratio
set output 'fuel_mass.png.tmp'
set xlabel 't (TU)'
set ylabel 'mass fraction'
plot 'fuel.csv' every ::1 using 1:8 with lines lc rgb 'black' title 'm'
unset output
