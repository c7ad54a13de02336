# Tests of perception/people (issue #8).
