set terminal pngcairo size 900,600 font 'Sans,12'
set output 'docs/figures/bench_cost_growth.png'
set datafile separator ','
set logscale xy
set xlabel 'N'
set ylabel 'CPU seconds per simulated cycle'
set key top left
set title 'Cost growth at the paper''s density, Gamma = 2.0'
plot 'bench/results/cost_growth.csv' u 1:2 w lp pt 7 t 'soft (dt = t_c/50)', 'bench/results/cost_growth.csv' u 1:3 w lp pt 5 t 'event-driven', x*8.57881e-06 dt 2 t 'linear'
