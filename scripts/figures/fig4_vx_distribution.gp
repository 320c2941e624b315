## shaker reproduce: {{figures}} are filled in by C++; edit the rest freely.
reset
set key top left
set output '{{figures}}/fig4_vx_distribution.png'
set logscale y
set yrange [1e-5:2]
set xrange [-6:6]
set xlabel 'v_x / v_{rms}'
set ylabel 'P(v_x / v_{rms})'
set title 'Fig. 4: horizontal velocity distribution; inset kurtosis against T_H/T_V'
set multiplot
plot S.'_vx_G6.dat' w l lw 2 t 'soft Gamma = 6', S.'_vx_G0.8.dat' w l lw 2 t 'soft Gamma = 0.8', E.'_vx_G6.dat' w l dt 2 lw 2 t 'ed Gamma = 6', E.'_vx_G0.8.dat' w l dt 2 lw 2 t 'ed Gamma = 0.8', exp(-x*x/2)/sqrt(2*pi) lc rgb 'black' t 'Gaussian'
set origin 0.58,0.12
set size 0.38,0.38
unset logscale y
set autoscale
unset title
set xlabel 'T_H/T_V'
set ylabel 'kappa'
set key off
plot S.'_sweep.dat' u 8:6 w p pt 7, E.'_sweep.dat' u 8:6 w p pt 5
unset multiplot
set origin 0,0
set size 1,1
set key top left
