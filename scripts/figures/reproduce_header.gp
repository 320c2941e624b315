## shaker reproduce: {{data}} and the fits' Γ_c are filled in by C++ (data paths, fit results); edit the rest
## freely. Temperatures are in cm²/s², the paper's unit, so that the figures read against its own.
set terminal pngcairo size 900,650 font 'Sans,12'
set key top left
S = '{{data}}/soft'
E = '{{data}}/ed'
# Γ_c of each backend, marked on every figure against Γ.
soft_gc = {{soft_gamma_c}}
ed_gc = {{ed_gamma_c}}
# The paper's Γ_c = 0.763 and its experiment's 0.77 (grey, dotted and thin), on every figure against Γ: @mark_paper.
mark_paper = "set arrow 10 from 0.763, graph 0 to 0.763, graph 1 nohead dt 3 lc rgb 'gray40'; set arrow 11 from 0.77, graph 0 to 0.77, graph 1 nohead lw 0.5 lc rgb 'gray60'; set label 10 'paper 0.763, experiment 0.77' at 0.77, graph 0.04 left offset 0.5,0 tc rgb 'gray40' font ',9'"
