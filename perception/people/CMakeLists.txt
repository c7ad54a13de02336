# hestia::perception people: learning and recognising known people (issue #8).
