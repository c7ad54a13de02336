% only comments: a caretaker's notes with no facts yet
% TODO: write the rooms after the visit on Monday
/* kitchen, bedroom, hall;
   the back door sticks */
