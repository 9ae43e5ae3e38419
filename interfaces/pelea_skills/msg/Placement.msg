# Where one tracked body is: a person or robot id and the named zone it is in.
string id
string zone
