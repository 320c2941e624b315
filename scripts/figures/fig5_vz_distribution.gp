## shaker reproduce: {{figures}} are filled in by C++; edit the rest freely.
## The vertical velocity distribution below Γ_c (Γ = 0.6), from states sampled at dithered phases (not
## aliased by the plate's period).
reset
set key top left
set output '{{figures}}/fig5_vz_distribution.png'
set autoscale
set logscale y
set format y '10^{%L}'
set xlabel 'v_z [m/s]'
set ylabel 'P(v_z) [s/m]'
set title 'Fig. 5: vertical velocity distribution at Γ = 0.6 (clusters and gas)'
plot S.'_vz_G0.6.dat' w l lw 2 t 'soft', E.'_vz_G0.6.dat' w l lw 2 t 'hard'
unset logscale y
set format y '%g'
