set terminal pngcairo size 900,600 font 'Sans,12'
set output 'docs/figures/bench_observable_accuracy.png'
set datafile separator ','
set logscale xy
set xlabel 'CPU seconds per simulated cycle'
set ylabel '|T_H error| (relative to soft t_c/200)'
set title 'Accuracy of T_H against cost, N = 2000'
set key outside right
plot for [G in '6 2 1 0.8'] 'bench/results/observable_accuracy.csv' u (strcol(1) eq G ? $3 : 1/0):(abs($4)) w p ps 1.5 pt 7 t 'Gamma = '.G
