set terminal pngcairo size 900,600 font 'Sans,12'
set output 'docs/figures/bench_large_run.png'
set datafile separator ','
set logscale x
set xlabel 'N'
set ylabel 'particle-steps per second'
set key top right
set title 'One soft-sphere run on threads, paper density, Gamma = 2'
plot for [t in '1 2 '] sprintf("< awk -F, '$2 == %s' bench/results/large_run.csv", t) u 1:3 w lp pt 7 lw 2 t sprintf('%s thread(s)', t)
