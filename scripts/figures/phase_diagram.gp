## shaker phase-diagram: {{data}}, {{png}}, {{backend}} and {{nu_values}} (the grid's frequencies) are filled in
## by C++; edit the rest freely. No system(): paths must never reach a shell.
set terminal pngcairo size 1300,560 font 'sans,11'
set output '{{png}}'
set datafile separator ','
set datafile missing 'nan'
set multiplot layout 1,2 title 'Γ_c(ρ, ν), {{backend}} backend'
set xlabel 'filling fraction ρ'
set ylabel 'plate frequency ν [Hz]'
set cblabel 'Γ_c'
set palette rgbformulae 33,13,10
set key off
set offsets 0.05, 0.05, 8, 8
plot '{{data}}' skip 1 using 1:2:3 with points pt 5 ps 7 lc palette, \
     '' skip 1 using 1:2:(sprintf('%.3f\n±%.3f', $3, $4)) with labels font 'sans,8'
unset offsets
set xlabel 'filling fraction ρ'
set ylabel 'Γ_c'
set key outside right top
set offsets 0.03, 0.03, 0, 0
plot for [nu in '{{nu_values}}'] '{{data}}' skip 1 using ($2 == nu ? $1 : 1/0):3:4 with yerrorlines title sprintf('ν = %s Hz', nu)
unset multiplot
