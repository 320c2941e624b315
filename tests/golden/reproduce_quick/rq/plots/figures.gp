set terminal pngcairo size 900,650 font 'Sans,12'
set key top left
S = 'OUT/rq/plots/soft'
E = 'OUT/rq/plots/ed'
reset
set key top left
set output 'OUT/rq/docs/figures/fig2_temperatures.png'
set logscale y
set xlabel 'Gamma'
set ylabel 'temperature [cm^2/s^2]'
set title 'Fig. 2: T_H and T_V against Gamma'
plot S.'_sweep.dat' u 1:2:3 w yerrorlines t 'T_H soft', S.'_sweep.dat' u 1:4:5 w yerrorlines t 'T_V soft', E.'_sweep.dat' u 1:2:3 w yerrorlines t 'T_H ed', E.'_sweep.dat' u 1:4:5 w yerrorlines t 'T_V ed'
unset logscale y
reset
set key top left
set output 'OUT/rq/docs/figures/fig3_critical.png'
set xlabel 'Gamma'
set multiplot layout 1,2 title 'Fig. 3: T_H near Gamma_c with the fit T_H = B (Gamma - Gamma_c)'
set xrange [0.5:1.3]
set yrange [0:*]
set ylabel 'T_H [cm^2/s^2]'
set samples 400
fs(x) = (x > 0.879799 && x < 1.1) ? 54.4778 * (x - 0.879799) : 1/0
fe(x) = (x > 0.518003 && x < 1.1) ? 152.761 * (x - 0.518003) : 1/0
set title 'soft'
plot S.'_sweep.dat' u 1:($1 <= 1.3 ? $2 : 1/0):3 w yerrorbars pt 7 t 'T_H', fs(x) lw 2 t 'fit, Gamma_c = 0.88'
set title 'ed'
plot E.'_sweep.dat' u 1:($1 <= 1.3 ? $2 : 1/0):3 w yerrorbars pt 5 t 'T_H', fe(x) lw 2 t 'fit, Gamma_c = 0.518'
unset multiplot
reset
set key top left
set output 'OUT/rq/docs/figures/fig4_vx_distribution.png'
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
reset
set key top left
set output 'OUT/rq/docs/figures/fig5_vz_distribution.png'
set autoscale
set logscale y
set xlabel 'v_z [m/s]'
set ylabel 'P(v_z)'
set title 'Fig. 5: vertical velocity distribution at Gamma = 0.6 (cluster-gas)'
plot S.'_vz_G0.6.dat' w l lw 2 t 'soft', E.'_vz_G0.6.dat' w l lw 2 t 'ed'
unset logscale y
reset
set key top right
set output 'OUT/rq/docs/figures/fig6_P0.png'
set autoscale
set yrange [0:1]
set xlabel 'Gamma'
set ylabel 'P_0'
set title 'Fig. 6: fraction P_0 moving with the plate'
plot S.'_sweep.dat' u 1:9:10 w yerrorlines t 'soft', E.'_sweep.dat' u 1:9:10 w yerrorlines t 'ed'
reset
set terminal pngcairo size 1000,1000 font 'Sans,11'
set output 'OUT/rq/docs/figures/fig1_positions_soft.png'
set multiplot layout 2,2 title 'Fig. 1 (soft): positions, instantaneous (left) and over 40 cycles (right)'
set size ratio -1
unset key
set xrange [0:0.0309978]
set yrange [0:0.0309978]
set xlabel 'x [m]'
set ylabel 'y [m]'
set datafile separator whitespace
set title 'Gamma = 1.000'
plot 'OUT/rq/plots/soft_point_1.000.xyz' every ::2 u 2:3 w p pt 7 ps 0.35
set datafile separator ','
plot 'OUT/rq/plots/soft_point_1.000.csv' every ::1 u 2:3 w d
set datafile separator whitespace
set title 'Gamma = 0.600'
plot 'OUT/rq/plots/soft_point_0.600.xyz' every ::2 u 2:3 w p pt 7 ps 0.35
set datafile separator ','
plot 'OUT/rq/plots/soft_point_0.600.csv' every ::1 u 2:3 w d
set datafile separator whitespace
unset multiplot
reset
set terminal pngcairo size 1000,1000 font 'Sans,11'
set output 'OUT/rq/docs/figures/fig1_positions_ed.png'
set multiplot layout 2,2 title 'Fig. 1 (ed): positions, instantaneous (left) and over 40 cycles (right)'
set size ratio -1
unset key
set xrange [0:0.0309978]
set yrange [0:0.0309978]
set xlabel 'x [m]'
set ylabel 'y [m]'
set datafile separator whitespace
set title 'Gamma = 1.000'
plot 'OUT/rq/plots/ed_point_1.000.xyz' every ::2 u 2:3 w p pt 7 ps 0.35
set datafile separator ','
plot 'OUT/rq/plots/ed_point_1.000.csv' every ::1 u 2:3 w d
set datafile separator whitespace
set title 'Gamma = 0.600'
plot 'OUT/rq/plots/ed_point_0.600.xyz' every ::2 u 2:3 w p pt 7 ps 0.35
set datafile separator ','
plot 'OUT/rq/plots/ed_point_0.600.csv' every ::1 u 2:3 w d
set datafile separator whitespace
unset multiplot
