"""The command ``python -m helpers.practice`` (exam, variant, exams, grade, moodle): its code is
``helpers.publish.cli``; this package only keeps the command's name."""
