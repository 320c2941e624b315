set terminal pngcairo size 900,600 font 'Sans,12'
set output 'docs/figures/bench_collision_accuracy.png'
set logscale xy
set datafile separator ','
set xlabel 't_c / dt'
set ylabel 'error against the exact (GSL) collision'
set key bottom left
set format y '10^{%L}'
set title 'Soft contact law as integrated: worst of 60 onset phases'
plot '< grep "pair head-on" bench/results/collision_accuracy.csv' u 1:4 w lp pt 7 t 'pair head-on, restitution', '< grep "pair oblique" bench/results/collision_accuracy.csv' u 1:4 w lp pt 5 t 'pair oblique, restitution', '< grep "pair oblique" bench/results/collision_accuracy.csv' u 1:6 w lp dt 3 pt 5 t 'pair oblique, tangential', '< grep "wall oblique" bench/results/collision_accuracy.csv' u 1:4 w lp pt 9 t 'wall oblique, restitution', '< grep "wall oblique" bench/results/collision_accuracy.csv' u 1:6 w lp dt 3 pt 9 t 'wall oblique, tangential', '< grep "drop on vibrating plate" bench/results/collision_accuracy.csv' u 1:4 w lp pt 11 t 'drop on vibrating plate, restitution', '< grep "drop on vibrating plate" bench/results/collision_accuracy.csv' u 1:6 w lp dt 3 pt 11 t 'drop on vibrating plate, tangential', 0.3*(x/5)**-2 dt 2 lc rgb 'black' t 'slope -2'
set output 'docs/figures/bench_collision_accuracy_cost.png'
set xlabel 'cost: steps per pair contact (t_c / dt)'
set ylabel 'worst restitution error'
set title 'What second order buys: restitution error at equal cost'
set key bottom left
plot '< grep "pair head-on" bench/results/collision_accuracy.csv' u 1:4 w lp pt 7 t 'pair head-on, cell-averaged (second order)', '< grep "pair head-on" bench/results/collision_accuracy_pointwise.csv' u 1:4 w lp dt 2 pt 6 t 'pair head-on, pointwise (first order)', '< grep "drop on vibrating plate" bench/results/collision_accuracy.csv' u 1:4 w lp pt 7 t 'drop on vibrating plate, cell-averaged (second order)', '< grep "drop on vibrating plate" bench/results/collision_accuracy_pointwise.csv' u 1:4 w lp dt 2 pt 6 t 'drop on vibrating plate, pointwise (first order)'
