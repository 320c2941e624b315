## How slow is slow enough (docs/CLAIMS.md): T_H against Γ for the paper's ramp A/A0 = 1 - t/τ at each τ
## (the list taus) and for the quasi-static sweep, each backend, on log axes so that the approach to Γ_c shows. Every table is a
## sweep.csv (columns Gamma, T_H, T_H_err, ...); set the file names with -e, e.g.
##   gnuplot -e "dir='reproduce/plots'" scripts/figures/ramp_tau.gp
if (!exists("dir")) dir = 'reproduce/plots'
if (!exists("png")) png = dir . '/ramp_tau.png'
if (!exists("taus")) taus = '100 300 1000'
set terminal pngcairo size 1300,560 font 'sans,11'
set output png
set datafile separator ','
set multiplot layout 1,2 title 'T_H through the transition: the ramp at each τ and the quasi-static sweep (N = 2000, one seed)'
set logscale y
set format y '10^{%L}'
set xlabel 'Γ = A ω^2 / g'
set ylabel 'T_H [cm^2/s^2]'
set xrange [0.4:1.6]
set key left top
# The paper's Γ_c = 0.763 and its experiment's 0.77.
set arrow 10 from 0.763, graph 0 to 0.763, graph 1 nohead dt 3 lc rgb 'gray40'
set arrow 11 from 0.77, graph 0 to 0.77, graph 1 nohead lw 0.5 lc rgb 'gray60'
if (!exists("cycles")) cycles = 150
do for [b in 'soft ed'] {
  set title (b eq 'soft' ? 'soft spheres (paper γ_n = 200 s^{-1})' : 'hard spheres (e = 0.95, smooth)')
  plot for [t in taus] dir . '/ramp_' . b . '_tau' . t . '.csv' skip 1 u 1:($2 * 1e4) w l lw 1.5 title 'ramp, τ = ' . t . ' s', \
       dir . '/quasistatic_' . b . '.csv' skip 1 u 1:($2 * 1e4):($3 * 1e4) w yerrorbars pt 7 ps 0.8 lc rgb 'black' \
       title sprintf('quasi-static, %d cycles a point', cycles)
}
unset multiplot
