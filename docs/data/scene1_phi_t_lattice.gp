# gnuplot docs/data/scene1_phi_t_lattice.gp (from the repository root): docs/images/scene1_phi_t_lattice.png
set datafile separator ','
set terminal pngcairo size 900,500 font ',11'
set output 'docs/images/scene1_phi_t_lattice.png'
set title "Scene 1: Phi of the view over time (lattice: 0.1 s knots, +-60 deg, its walk at 0.047 m)"
set xlabel 't (s)'
set ylabel 'Phi of the rendered view'
set key top right
set grid
set style rect fc lt -1 fs solid 0.08 noborder
set object 1 rect from 0,graph 0 to 1,graph 1
plot 'docs/data/scene1_phi_t_lattice.csv' using 1:2 with lines lw 2 lc rgb '#e62828' title 'none', \
     '' using 1:3 with lines lw 2 lc rgb '#888888' title 'greedy (0.065 m)', \
     '' using 1:4 with lines lw 2 lc rgb '#3cc8ff' title 'planned-ceres (0.086 m)', \
     '' using 1:5 with lines lw 2 lc rgb '#20a020' title 'lattice (0.047 m)'
