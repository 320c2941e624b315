## shaker reproduce: {{data}} and the fits' Γ_c are filled in by C++ (data paths, fit results); edit the rest
## freely. Temperatures are in cm²/s², the paper's unit, so that the figures read against its own.
set terminal pngcairo size 900,650 font 'Sans,12'
set key top left
S = '{{data}}/soft'
E = '{{data}}/ed'
# Γ_c of each backend, marked on every figure against Γ.
soft_gc = {{soft_gamma_c}}
ed_gc = {{ed_gamma_c}}
