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
set terminal pngcairo size 1100,1000 font 'Sans,11'
set output 'OUT/rq/docs/figures/fig1_positions_soft.png'
set multiplot layout 2,2 title 'Fig. 1 (soft): the layer, discs to scale (left), and positions once a cycle over 40 cycles (right)'
set size ratio -1
unset key
set xrange [0:0.0309978]
set yrange [0:0.0309978]
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set format x '%g'
set format y '%g'
set xtics scale 0.5
set ytics scale 0.5
mm(v) = 1000 * v
set xrange [0:mm(0.0309978)]
set yrange [0:mm(0.0309978)]
set logscale cb
set cbrange [1e-5:1e-1]
set format cb '10^{%L}'
set cblabel 'horizontal speed [m/s]'
set cbtics add ('immobile' 0.00202073)
# The threshold's place on the log colour axis [1e-5, 1e-1]: blues below it, oranges above.
t = (log10(0.00202073) + 5) / 4
set palette defined (0 '#08306b', t '#6baed6', t + 0.002 '#fdd0a2', 1 '#a63603')
speed(vx, vy) = sqrt(vx**2 + vy**2) > 1e-5 ? sqrt(vx**2 + vy**2) : 1e-5
do for [g in '1.000 0.600'] {
  set datafile separator whitespace
  set title sprintf('Γ = %s', g)
  set colorbox
  plot sprintf('OUT/rq/plots/soft_point_%s.xyz', g) every ::2 u (mm($3)):(mm($4)):(mm($6)):(speed($7, $8)) \
       w circles fill solid 1.0 noborder lc palette
  unset colorbox
  set datafile separator ','
  plot sprintf('OUT/rq/plots/soft_point_%s.csv', g) every ::1 u (mm($2)):(mm($3)) w d lc rgb '#303090'
}
unset multiplot
reset
set terminal pngcairo size 1100,1000 font 'Sans,11'
set output 'OUT/rq/docs/figures/fig1_positions_ed.png'
set multiplot layout 2,2 title 'Fig. 1 (ed): the layer, discs to scale (left), and positions once a cycle over 40 cycles (right)'
set size ratio -1
unset key
set xrange [0:0.0309978]
set yrange [0:0.0309978]
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set format x '%g'
set format y '%g'
set xtics scale 0.5
set ytics scale 0.5
mm(v) = 1000 * v
set xrange [0:mm(0.0309978)]
set yrange [0:mm(0.0309978)]
set logscale cb
set cbrange [1e-5:1e-1]
set format cb '10^{%L}'
set cblabel 'horizontal speed [m/s]'
set cbtics add ('immobile' 0.00202073)
# The threshold's place on the log colour axis [1e-5, 1e-1]: blues below it, oranges above.
t = (log10(0.00202073) + 5) / 4
set palette defined (0 '#08306b', t '#6baed6', t + 0.002 '#fdd0a2', 1 '#a63603')
speed(vx, vy) = sqrt(vx**2 + vy**2) > 1e-5 ? sqrt(vx**2 + vy**2) : 1e-5
do for [g in '1.000 0.600'] {
  set datafile separator whitespace
  set title sprintf('Γ = %s', g)
  set colorbox
  plot sprintf('OUT/rq/plots/ed_point_%s.xyz', g) every ::2 u (mm($3)):(mm($4)):(mm($6)):(speed($7, $8)) \
       w circles fill solid 1.0 noborder lc palette
  unset colorbox
  set datafile separator ','
  plot sprintf('OUT/rq/plots/ed_point_%s.csv', g) every ::1 u (mm($2)):(mm($3)) w d lc rgb '#303090'
}
unset multiplot
