set terminal pngcairo size 900,600 font 'Sans,12'
set output 'docs/figures/bench_collision_accuracy.png'
set logscale xy
set datafile separator ','
set xlabel 't_c / dt'
set ylabel 'error against the exact (GSL) collision'
set key bottom left
set format y '10^{%L}'
set title 'Soft contact law as integrated: worst of 60 onset phases'
plot 'bench/results/collision_accuracy.csv' u (strcol(3) eq 'pair head-on' ? $1 : 1/0):4 w lp pt 7 t 'pair head-on, restitution', 'bench/results/collision_accuracy.csv' u (strcol(3) eq 'pair oblique' ? $1 : 1/0):4 w lp pt 5 t 'pair oblique, restitution', 'bench/results/collision_accuracy.csv' u (strcol(3) eq 'pair oblique' ? $1 : 1/0):6 w lp dt 3 pt 5 t 'pair oblique, tangential', 'bench/results/collision_accuracy.csv' u (strcol(3) eq 'wall oblique' ? $1 : 1/0):4 w lp pt 9 t 'wall oblique, restitution', 'bench/results/collision_accuracy.csv' u (strcol(3) eq 'wall oblique' ? $1 : 1/0):6 w lp dt 3 pt 9 t 'wall oblique, tangential', 'bench/results/collision_accuracy.csv' u (strcol(3) eq 'drop on vibrating plate' ? $1 : 1/0):4 w lp pt 11 t 'drop on vibrating plate, restitution', 'bench/results/collision_accuracy.csv' u (strcol(3) eq 'drop on vibrating plate' ? $1 : 1/0):6 w lp dt 3 pt 11 t 'drop on vibrating plate, tangential', 0.3*(x/5)**-2 dt 2 lc rgb 'black' t 'slope -2'
