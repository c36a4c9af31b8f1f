# beams: an empty list
beams: []
run: {t_end: 1}
