x:m<lt asee="ankle" type="-->
ocity limits 5 rad/s.

  <link namel I