set terminal pngcairo size 800,500
set output 'fuel_sweep.png.tmp'
set xlabel 'tf / tf_{min}'
set ylabel 'propellant mass fraction m_p'
plot 'fuel_sweep.dat' using 1:2 with linespoints pt 7 title '10N'
unset output
