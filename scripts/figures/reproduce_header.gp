## shaker reproduce: {{data}} are filled in by C++ (data paths, fit results); edit the rest freely.
set terminal pngcairo size 900,650 font 'Sans,12'
set key top left
S = '{{data}}/soft'
E = '{{data}}/ed'
