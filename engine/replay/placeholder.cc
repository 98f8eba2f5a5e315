// placeholder: replaced when the module gets its first source
