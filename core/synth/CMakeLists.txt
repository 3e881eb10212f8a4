# module synth
