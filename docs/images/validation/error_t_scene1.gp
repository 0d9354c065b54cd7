# Re-plot with: gnuplot error_t_scene1.gp (reads the two CSVs, the error_t.csv of guidefield truth --trajectory
# on out/scene1_alpha20/trajectory_guided.csv and trajectory_unguided.csv)
set datafile separator ','
set key top right box opaque
set grid
set title 'Scene 1 (alpha 20): true error of the view shown, guided (argmin texture) and unguided (nearest camera)' noenhanced
set xlabel 't (s)'
set ylabel 'true error E (MAE, linear RGB)'
set y2label 'Phi_c of the view shown (Eq. 2)' noenhanced
set y2tics
set ytics nomirror
set terminal pngcairo size 900,520 noenhanced font 'Helvetica,12'
set output 'error_t_scene1.png'
plot 'error_t_scene1_guided.csv' every ::1 using 1:2 with lines lw 2 title 'E, guided', \
     'error_t_scene1_unguided.csv' every ::1 using 1:3 with lines lw 2 title 'E, unguided', \
     'error_t_scene1_guided.csv' every ::1 using 1:4 axes x1y2 with lines lw 1 dt 2 title 'Phi, guided', \
     'error_t_scene1_unguided.csv' every ::1 using 1:5 axes x1y2 with lines lw 1 dt 2 title 'Phi, unguided'
