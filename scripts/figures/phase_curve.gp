## shaker phase-diagram with one key: {{data}}, {{png}}, {{backend}}, the key {{x_key}} and its title
## {{x_title}} are filled in by C++; edit the rest freely. No system(): paths must never reach a shell.
set terminal pngcairo size 800,560 font 'sans,11'
set output '{{png}}'
set datafile separator ','
set datafile missing 'nan'
set title 'Γ_c({{x_key}}), {{backend}} backend'
set xlabel '{{x_title}}'
set ylabel 'Γ_c'
set key off
set offsets graph 0.05, graph 0.05, 0, 0
plot '{{data}}' skip 1 using 1:2:3 with yerrorlines pt 7
