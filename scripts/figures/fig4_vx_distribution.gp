## shaker reproduce: {{figures}} are filled in by C++; edit the rest freely.
## The horizontal velocity distribution, soft (solid) and hard (dashed), in the gas (Γ = 6) and near Γ_c
## (Γ = 0.8 and 1.05 Γ_c of each backend), against the Gaussian (κ = 3) and the unit-variance exponential
## (κ = 6). The inset (top right, clear of the tails) is the kurtosis κ against T_H/T_V
## over the whole sweep.
reset
set key bottom center font ',10'
set output '{{figures}}/fig4_vx_distribution.png'
set logscale y
set format y '10^{%L}'
set yrange [1e-5:2]
set xrange [-6:6]
set xlabel 'v_x / v_{rms}'
set ylabel 'P(v_x / v_{rms})'
set title 'Fig. 4: horizontal velocity distribution; inset: κ against T_H/T_V'
set multiplot
plot S.'_vx_G6.dat' w l lw 2 lc rgb '#9400d3' t 'soft Γ = 6', S.'_vx_G0.8.dat' w l lw 2 lc rgb '#009e73' t 'soft Γ = 0.8', \
     S.'_vx_matched.dat' w l lw 2 lc rgb '#e69f00' t 'soft Γ = {{soft_matched_gamma}} (1.05 Γ_c)', \
     E.'_vx_G6.dat' w l dt 2 lw 2 lc rgb '#9400d3' t 'hard Γ = 6', E.'_vx_G0.8.dat' w l dt 2 lw 2 lc rgb '#009e73' t 'hard Γ = 0.8', \
     E.'_vx_matched.dat' w l dt 2 lw 2 lc rgb '#e69f00' t 'hard Γ = {{ed_matched_gamma}} (1.05 Γ_c)', \
     exp(-x*x/2)/sqrt(2*pi) lc rgb 'black' t 'Gaussian (κ = 3)', \
     exp(-sqrt(2)*abs(x))/sqrt(2) dt 3 lw 2 lc rgb 'black' t 'exponential (κ = 6)'
set origin 0.62,0.55
set size 0.36,0.36
unset logscale y
set format y '%g'
set autoscale
unset title
set xlabel 'T_H/T_V' font ',9'
set ylabel 'κ' font ',9'
set tics font ',8'
set key top right font ',8'
plot S.'_sweep.dat' u 8:6 w p pt 7 ps 0.6 lc rgb '#9400d3' t 'soft', E.'_sweep.dat' u 8:6 w p pt 5 ps 0.6 lc rgb '#56b4e9' t 'hard'
unset multiplot
set origin 0,0
set size 1,1
set tics font ',12'
set key top left
