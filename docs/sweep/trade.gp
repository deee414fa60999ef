# lt3b sweep trade plots, run in this directory as gnuplot trade.gp. Each image is written as NAME.tmp, which lt3b renames
# once gnuplot has succeeded.
set encoding utf8

reset
set terminal pngcairo enhanced font 'Sans,12' size 1300,600
set output 'trade_tf.png.tmp'
set multiplot layout 1,2 title 'lt3b sweep: flight time against thrust'
set grid
set logscale xy
set key top right box opaque
set autoscale fix
set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1
set xtics (0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set ytics (0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set xlabel 'thrust T [N]'
set ylabel 't_f [TU]'
plot 'trade.dat' index 0 using 1:($10 == 0 ? $3 : NaN) with points lt 1 pt 7 ps 1.3 title 'extremal (converged)', 'trade.dat' index 0 using 1:($10 == 1 ? $3 : NaN) with points lt 4 pt 9 ps 1.5 title 'extremal, by continuation in thrust', 'trade.dat' index 0 using 1:2 with points lt 2 pt 6 ps 1.3 title 'approximate', 'trade.dat' index 1 using 1:2 with linespoints lt 3 pt 5 title 'fastest feasible'
unset logscale y
set ytics autofreq
set ylabel 'T t_f [N TU]'
plot 'trade.dat' index 0 using 1:($10 == 0 ? $5 : NaN) with points lt 1 pt 7 ps 1.3 title 'extremal (converged)', 'trade.dat' index 0 using 1:($10 == 1 ? $5 : NaN) with points lt 4 pt 9 ps 1.5 title 'extremal, by continuation in thrust', 'trade.dat' index 0 using 1:4 with points lt 2 pt 6 ps 1.3 title 'approximate', 'trade.dat' index 1 using 1:4 with linespoints lt 3 pt 5 title 'fastest feasible'
unset multiplot
unset output

reset
set terminal svg enhanced font 'Sans,12' background '#ffffff' size 1300,600
set output 'trade_tf.svg.tmp'
set multiplot layout 1,2 title 'lt3b sweep: flight time against thrust'
set grid
set logscale xy
set key top right box opaque
set autoscale fix
set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1
set xtics (0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set ytics (0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set xlabel 'thrust T [N]'
set ylabel 't_f [TU]'
plot 'trade.dat' index 0 using 1:($10 == 0 ? $3 : NaN) with points lt 1 pt 7 ps 1.3 title 'extremal (converged)', 'trade.dat' index 0 using 1:($10 == 1 ? $3 : NaN) with points lt 4 pt 9 ps 1.5 title 'extremal, by continuation in thrust', 'trade.dat' index 0 using 1:2 with points lt 2 pt 6 ps 1.3 title 'approximate', 'trade.dat' index 1 using 1:2 with linespoints lt 3 pt 5 title 'fastest feasible'
unset logscale y
set ytics autofreq
set ylabel 'T t_f [N TU]'
plot 'trade.dat' index 0 using 1:($10 == 0 ? $5 : NaN) with points lt 1 pt 7 ps 1.3 title 'extremal (converged)', 'trade.dat' index 0 using 1:($10 == 1 ? $5 : NaN) with points lt 4 pt 9 ps 1.5 title 'extremal, by continuation in thrust', 'trade.dat' index 0 using 1:4 with points lt 2 pt 6 ps 1.3 title 'approximate', 'trade.dat' index 1 using 1:4 with linespoints lt 3 pt 5 title 'fastest feasible'
unset multiplot
unset output

reset
set terminal pngcairo enhanced font 'Sans,12' size 1000,600
set output 'trade_propellant.png.tmp'
set title 'lt3b sweep: propellant against thrust'
set grid
set logscale x
set xtics (0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set autoscale xfix
set offsets graph 0.05, graph 0.05, 0, 0
set key top left box opaque
set xlabel 'thrust T [N]'
set ylabel 'propellant m_p (fraction of the initial mass)'
plot 'trade.dat' index 0 using 1:7 with points lt 1 pt 7 ps 1.3 title 'extremal (converged)', 'trade.dat' index 0 using 1:6 with points lt 2 pt 6 ps 1.3 title 'approximate'
unset output

reset
set terminal svg enhanced font 'Sans,12' background '#ffffff' size 1000,600
set output 'trade_propellant.svg.tmp'
set title 'lt3b sweep: propellant against thrust'
set grid
set logscale x
set xtics (0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set autoscale xfix
set offsets graph 0.05, graph 0.05, 0, 0
set key top left box opaque
set xlabel 'thrust T [N]'
set ylabel 'propellant m_p (fraction of the initial mass)'
plot 'trade.dat' index 0 using 1:7 with points lt 1 pt 7 ps 1.3 title 'extremal (converged)', 'trade.dat' index 0 using 1:6 with points lt 2 pt 6 ps 1.3 title 'approximate'
unset output

reset
set terminal pngcairo enhanced font 'Sans,12' size 1000,600
set output 'trade_fastest.png.tmp'
set title 'lt3b sweep: the fastest feasible extremal per thrust level'
set grid
set logscale xy
set key top right box opaque
set xlabel 'thrust T [N]'
set ylabel 't_f [TU]'
set autoscale fix
set xtics (0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set ytics (0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set offsets graph 0.05, graph 0.1, graph 0.2, graph 0.05
plot 'trade.dat' index 1 using 1:2 with linespoints lt 3 pt 5 ps 1.3 title 'fastest feasible extremal', 'trade.dat' index 1 using 1:2:5 with labels offset 0,1.2 notitle
unset output

reset
set terminal svg enhanced font 'Sans,12' background '#ffffff' size 1000,600
set output 'trade_fastest.svg.tmp'
set title 'lt3b sweep: the fastest feasible extremal per thrust level'
set grid
set logscale xy
set key top right box opaque
set xlabel 'thrust T [N]'
set ylabel 't_f [TU]'
set autoscale fix
set xtics (0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set ytics (0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50)
set offsets graph 0.05, graph 0.1, graph 0.2, graph 0.05
plot 'trade.dat' index 1 using 1:2 with linespoints lt 3 pt 5 ps 1.3 title 'fastest feasible extremal', 'trade.dat' index 1 using 1:2:5 with labels offset 0,1.2 notitle
unset output
