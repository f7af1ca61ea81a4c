# gnuplot -e "data='FILE'; out='PNG'" tools/performance_figure.gp  (scripts/performance_figure.sh)
set terminal pngcairo size 1000,480 font "sans,11"
set output out
set title "Cost of one contact-step, double, one core (min of 5; lower is better)"
set style data histograms
set style histogram clustered gap 1.5
set style fill solid 0.85 border -1
set boxwidth 0.9
set ylabel "ns per contact-step"
set yrange [0:45]
set grid ytics
set key top right
set xtics rotate by -20 scale 0 noenhanced
set arrow 1 from graph 0, first 25 to graph 1, first 25 nohead dt 2 lc rgb "#c04040"
set arrow 2 from graph 0, first 12 to graph 1, first 12 nohead dt 2 lc rgb "#4040c0"
set arrow 3 from graph 0.71, first 10 to graph 1, first 10 nohead dt 3 lw 2 lc rgb "#208020"
plot data u 2:xtic(1) title "scalar, 10^6 contacts (GCC)" lc rgb "#999999", \
     '' u 4 title "batched, 10^6 (GCC)" lc rgb "#e6a040", \
     '' u 6 title "batched, 10^6 (Clang)" lc rgb "#5080d0", \
     '' u 3 title "batched, 10^3 in cache (GCC)" lc rgb "#f5d7a0", \
     '' u 5 title "batched, 10^3 in cache (Clang)" lc rgb "#b0c8f0", \
     NaN w l dt 2 lc rgb "#c04040" title "goal: scalar, parallel full, 25 ns", \
     NaN w l dt 2 lc rgb "#4040c0" title "goal: batched, parallel full, 12 ns", \
     NaN w l dt 3 lw 2 lc rgb "#208020" title "goal: unbonded only, 10 ns"
