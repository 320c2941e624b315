## shaker reproduce: {{figures}} are filled in by C++; edit the rest freely.
reset
set key top right
set output '{{figures}}/fig6_P0.png'
set autoscale
set yrange [0:1]
set xlabel 'Gamma'
set ylabel 'P_0'
set title 'Fig. 6: fraction P_0 moving with the plate'
plot S.'_sweep.dat' u 1:9:10 w yerrorlines t 'soft', E.'_sweep.dat' u 1:9:10 w yerrorlines t 'ed'
