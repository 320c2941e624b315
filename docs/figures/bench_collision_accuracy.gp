set terminal pngcairo size 900,600 font 'Sans,12'
set output '../../docs/figures/bench_collision_accuracy.png'
set logscale xy
set datafile separator ','
set xlabel 't_c / dt'
set ylabel 'restitution error'
set key bottom left
set title 'Soft contact law: restitution error against time step (worst of 5 onset phases)'
plot 'collision_accuracy.csv' u (strcol(3) eq 'pair head-on' ? $1 : 1/0):4 w lp pt 7 t 'pair head-on', 'collision_accuracy.csv' u (strcol(3) eq 'pair oblique' ? $1 : 1/0):4 w lp pt 5 t 'pair oblique', 'collision_accuracy.csv' u (strcol(3) eq 'wall oblique' ? $1 : 1/0):4 w lp pt 9 t 'wall oblique', 0.3*(x/5)**-2 dt 2 lc rgb 'black' t 'slope -2'
