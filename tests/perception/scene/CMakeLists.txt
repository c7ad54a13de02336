# Tests of perception/scene (issue #7).
