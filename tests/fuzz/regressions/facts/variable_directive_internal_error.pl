:- X.
room(a).
