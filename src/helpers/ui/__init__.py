"""What a reader sees: slider panels (``panel``), robot drawings (``drawing``, ``arm3d``), LaTeX
display of symbolic results (``latex``) and the accessible, self-contained animation player
(``animation``). Only exams and notebooks use this layer."""
