## shaker reproduce: {{data}}, {{figures}} and the fits' numbers are filled in by C++; edit the rest freely.
## T_H near Γ_c and the linear fit; filled symbols are the points the fit used, open ones the rest.
reset
set key top left
set output '{{figures}}/fig3_critical.png'
set xlabel 'Γ = A ω^2 / g'
set multiplot layout 1,2 title 'Fig. 3: T_H near Γ_c with the fit T_H = B (Γ − Γ_c); filled: the fitted points'
set xrange [0.4:1.3]
set yrange [0:*]
set ylabel 'T_H [cm^2/s^2]'
set samples 400
fs(x) = (x > {{soft_gamma_c}} && x < {{soft_gamma_hi}}) ? {{soft_slope_cm2_s2}} * (x - {{soft_gamma_c}}) : 1/0
fe(x) = (x > {{ed_gamma_c}} && x < {{ed_gamma_hi}}) ? {{ed_slope_cm2_s2}} * (x - {{ed_gamma_c}}) : 1/0
in_s(g) = g >= {{soft_gamma_lo}} - 1e-9 && g <= {{soft_gamma_hi}} + 1e-9
in_e(g) = g >= {{ed_gamma_lo}} - 1e-9 && g <= {{ed_gamma_hi}} + 1e-9
set title 'soft'
set arrow 1 from soft_gc, graph 0 to soft_gc, graph 1 nohead dt 2
@mark_paper
plot S.'_sweep.dat' u 1:($1 <= 1.3 && in_s($1) ? $2 : 1/0):3 w yerrorbars pt 7 lc rgb '#9400d3' t 'T_H, fitted', \
     S.'_sweep.dat' u 1:($1 <= 1.3 && !in_s($1) ? $2 : 1/0):3 w yerrorbars pt 6 lc rgb '#9400d3' t 'T_H, not fitted', \
     fs(x) lw 2 lc rgb 'black' t 'fit, Γ_c = {{soft_gamma_c_3}}'
set title 'event-driven'
set arrow 1 from ed_gc, graph 0 to ed_gc, graph 1 nohead dt 2
@mark_paper
plot E.'_sweep.dat' u 1:($1 <= 1.3 && in_e($1) ? $2 : 1/0):3 w yerrorbars pt 5 lc rgb '#56b4e9' t 'T_H, fitted', \
     E.'_sweep.dat' u 1:($1 <= 1.3 && !in_e($1) ? $2 : 1/0):3 w yerrorbars pt 4 lc rgb '#56b4e9' t 'T_H, not fitted', \
     fe(x) lw 2 lc rgb 'black' t 'fit, Γ_c = {{ed_gamma_c_3}}'
unset arrow
unset label 10
unset multiplot
