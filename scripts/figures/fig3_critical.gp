## shaker reproduce: {{data}}, {{figures}} and the fits' numbers are filled in by C++; edit the rest freely.
reset
set key top left
set output '{{figures}}/fig3_critical.png'
set xlabel 'Gamma'
set multiplot layout 1,2 title 'Fig. 3: T_H near Gamma_c with the fit T_H = B (Gamma - Gamma_c)'
set xrange [0.5:1.3]
set yrange [0:*]
set ylabel 'T_H [cm^2/s^2]'
set samples 400
fs(x) = (x > {{soft_gamma_c}} && x < {{soft_gamma_hi}}) ? {{soft_slope_cm2_s2}} * (x - {{soft_gamma_c}}) : 1/0
fe(x) = (x > {{ed_gamma_c}} && x < {{ed_gamma_hi}}) ? {{ed_slope_cm2_s2}} * (x - {{ed_gamma_c}}) : 1/0
set title 'soft'
plot S.'_sweep.dat' u 1:($1 <= 1.3 ? $2 : 1/0):3 w yerrorbars pt 7 t 'T_H', fs(x) lw 2 t 'fit, Gamma_c = {{soft_gamma_c_3}}'
set title 'ed'
plot E.'_sweep.dat' u 1:($1 <= 1.3 ? $2 : 1/0):3 w yerrorbars pt 5 t 'T_H', fe(x) lw 2 t 'fit, Gamma_c = {{ed_gamma_c_3}}'
unset multiplot
