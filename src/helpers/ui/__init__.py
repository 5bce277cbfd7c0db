"""What a reader sees: slider panels (``panel``), robot drawings (``drawing``, ``arm3d``) and LaTeX
display of symbolic results (``latex``). Only exams and notebooks use this layer."""
