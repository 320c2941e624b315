set terminal pngcairo size 900,600 font 'Sans,12'
set output 'docs/figures/bench_large_run.png'
set datafile separator ','
set logscale x
set xlabel 'N'
set ylabel 'particle-steps per second'
set key bottom left
set title 'One soft-sphere run on threads, paper density, Gamma = 2'
plot for [t in '1 2 '] 'bench/results/large_run.csv' skip 1 u ($2 == t ? $1 : 1/0):3 w lp pt 7 t sprintf('%s thread(s)', t)
