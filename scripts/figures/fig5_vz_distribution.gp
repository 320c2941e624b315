## shaker reproduce: {{figures}} are filled in by C++; edit the rest freely.
reset
set key top left
set output '{{figures}}/fig5_vz_distribution.png'
set autoscale
set logscale y
set xlabel 'v_z [m/s]'
set ylabel 'P(v_z)'
set title 'Fig. 5: vertical velocity distribution at Gamma = 0.6 (cluster-gas)'
plot S.'_vz_G0.6.dat' w l lw 2 t 'soft', E.'_vz_G0.6.dat' w l lw 2 t 'ed'
unset logscale y
